// hdi plot: the reference's MATLAB post-processing plots, made by the hdisim Python package's plot scripts
// (python/hdisim/plots, matplotlib) from the legacy output files of a folder. This command finds the package and
// Python and hands over to `python3 -m hdisim.plots` (it replaces this process: its exit status is the plot's).
#include <fmt/core.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"

#ifndef HDI_PYTHON_EXECUTABLE
#define HDI_PYTHON_EXECUTABLE "python3"
#endif
#ifndef HDI_PYTHON_INSTALL_DIR
#define HDI_PYTHON_INSTALL_DIR "lib/python3/dist-packages"
#endif

namespace hdi::app {
namespace fs = std::filesystem;

namespace {
// The folder holding the hdisim package: $HDI_PYTHONPATH, else beside this executable in the build tree
// (build/<preset>/apps/hdi -> build/<preset>/python) or in the install prefix (bin/hdi -> lib/python3/...).
std::string package_folder() {
  if (const char* env = std::getenv("HDI_PYTHONPATH"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  for (const fs::path& candidate : {exe.parent_path().parent_path() / "python",
                                    exe.parent_path().parent_path() / HDI_PYTHON_INSTALL_DIR})
    if (fs::is_regular_file(candidate / "hdisim" / "plots" / "__init__.py", ec)) return candidate.string();
  return {};
}
}  // namespace

Action add_plot_command(CLI::App& app) {
  struct Args {
    std::string what, folder, out;
    int run = 1, point = 1, dpi = 110;
    double length = 0;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "plot",
      "Plot the legacy output files of a folder as the reference's MATLAB scripts do (PNG and PDF, matplotlib;\n"
      "the reference's files work too, gzipped ones as well). <what>:\n"
      "  steady (hdi fly):  grid, pressure (= p3d: surface and map), spacing, rail2d, rail3d, stiffness\n"
      "  dynamic (hdi dynamic):  history (a point's spacing), fly4p (points 1-4, pitch, roll), force1g, force1n,\n"
      "                         pressur1 (the last pressure, p2.dat)\n"
      "  all: every plot the folder's files allow\n"
      "Runs python3 -m hdisim.plots (the Python package of this build or install; HDI_PYTHON names another\n"
      "interpreter, HDI_PYTHONPATH another package folder). Exit status: 0 done, 1 a plot could not be made.\n"
      "Examples: hdi plot all out/fly\n"
      "          hdi plot pressure ../shared/cases/tfc3/reference-output/single --out out/plots\n"
      "          hdi plot history out/dyn --point 2");
  cmd->add_option("what", a->what, "the plot (see above)")->required();
  cmd->add_option("folder", a->folder, "the folder of output files")->required();
  cmd->add_option("-o,--out", a->out, "folder for the pictures (default: <folder>/plots)");
  cmd->add_option("--run", a->run, "run number NN of the steady files (pressNN.dat, ...)")->check(CLI::Range(1, 99));
  cmd->add_option("--point", a->point, "point of interest for history")->check(CLI::Range(1, 1000));
  cmd->add_option("--length", a->length, "slider length [mm] when neither result.dat nor rail.dat says it")
      ->check(CLI::Range(1e-3, 1e3));
  cmd->add_option("--dpi", a->dpi, "resolution of the PNG files (default 110)")->check(CLI::Range(10, 1200));
  return [a]() {
    const std::string pkg = package_folder();
    if (pkg.empty()) {
      fmt::print(stderr, "hdi plot: error: the hdisim Python package is not found beside this hdi (build with "
                         "HDI_PYTHON=ON, or set HDI_PYTHONPATH to the folder holding hdisim/)\n");
      return 1;
    }
    const char* py_env = std::getenv("HDI_PYTHON");
    const std::string python = py_env && *py_env ? py_env : HDI_PYTHON_EXECUTABLE;
    const char* old = std::getenv("PYTHONPATH");
    const std::string path = old && *old ? pkg + ":" + old : pkg;
    setenv("PYTHONPATH", path.c_str(), 1);
    if (!std::getenv("MPLBACKEND")) setenv("MPLBACKEND", "Agg", 1);
    std::vector<std::string> args{python, "-m", "hdisim.plots", a->what, a->folder};
    if (!a->out.empty()) args.insert(args.end(), {"--out", a->out});
    args.insert(args.end(), {"--run", std::to_string(a->run), "--point", std::to_string(a->point), "--dpi",
                             std::to_string(a->dpi)});
    if (a->length > 0) args.insert(args.end(), {"--length", fmt::format("{:.17g}", a->length)});
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    std::fflush(stdout);
    execvp(python.c_str(), argv.data());
    fmt::print(stderr, "hdi plot: error: cannot run {}: {} (Debian: apt-get install python3 python3-matplotlib)\n",
               python, std::strerror(errno));
    return 1;
  };
}

}  // namespace hdi::app
