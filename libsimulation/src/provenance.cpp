#include "hdi/simulation/provenance.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <system_error>

#include "hdi/core/build_info.hpp"
#include "hdi/core/digest.hpp"
#include "hdi/core/error.hpp"
#include "json_io.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hdi::simulation {
namespace fs = std::filesystem;

std::string Provenance::now_utc() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                     tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
}

Provenance Provenance::start(std::string job, std::vector<std::string> command_line, int threads_requested) {
  Provenance p;
  p.program = core::program_name();
  p.version = core::program_version();
  p.commit = core::program_commit();
  p.job = std::move(job);
  p.command_line = std::move(command_line);
  std::error_code ec;
  p.working_directory = fs::current_path(ec).string();
  char host[256] = {};
  p.host = gethostname(host, sizeof host - 1) == 0 ? std::string(host) : std::string("unknown");
  p.threads_requested = threads_requested;
#ifdef _OPENMP
  p.threads = threads_requested > 0 ? threads_requested : std::max(omp_get_max_threads(), 1);
#else
  p.threads = 1;
#endif
  p.start_time = now_utc();
  return p;
}

void Provenance::add_input(std::string role, const std::string& path) {
  ProvenanceInput f;
  f.role = std::move(role);
  f.path = path;
  f.sha256 = core::sha256_file(path);
  std::error_code ec;
  f.bytes = fs::file_size(path, ec);
  inputs.push_back(std::move(f));
}

void Provenance::add_model(std::string name, std::string value) {
  for (auto& [k, v] : models)
    if (k == name) {
      v = std::move(value);
      return;
    }
  models.emplace_back(std::move(name), std::move(value));
}

void Provenance::finish() { end_time = now_utc(); }

std::string Provenance::json() const { return detail::dump_json(detail::provenance_json(*this)); }

std::vector<std::string> Provenance::text_lines() const {
  std::vector<std::string> l;
  l.push_back(fmt::format("program {} (commit {}), job {}", program, commit, job));
  std::string cmd;
  for (const auto& a : command_line) cmd += (cmd.empty() ? "" : " ") + a;
  l.push_back("command line: " + (command_line.empty() ? std::string("(a library call)") : cmd));
  l.push_back("working directory: " + working_directory);
  for (const auto& f : inputs)
    l.push_back(fmt::format("input {}: {} ({} bytes, sha256 {})", f.role, f.path, f.bytes, f.sha256));
  std::string m;
  for (const auto& [k, v] : models) m += (m.empty() ? "" : ", ") + k + " = " + v;
  if (!m.empty()) l.push_back("models: " + m);
  if (!grid.empty()) l.push_back("grid: " + grid);
  l.push_back(fmt::format("threads: {} (requested {})", threads, threads_requested));
  l.push_back(fmt::format("host {}; started {}; ended {}", host, start_time, end_time.empty() ? "-" : end_time));
  return l;
}

std::string write_provenance(const fs::path& folder, const Provenance& provenance) {
  Provenance p = provenance;
  std::error_code ec;
  const fs::path base = fs::absolute(folder, ec).lexically_normal();
  for (auto& o : p.outputs) {
    const fs::path rel = fs::absolute(o, ec).lexically_normal().lexically_relative(base);
    if (!rel.empty() && *rel.begin() != "..") o = rel.string();
  }
  const fs::path path = folder / "provenance.json";
  detail::write_json_file(path, detail::provenance_json(p));
  return path.string();
}

Provenance read_provenance(const fs::path& file) {
  return detail::provenance_from_json(detail::read_json_file(file), file.string());
}

}  // namespace hdi::simulation
