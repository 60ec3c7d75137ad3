// The ssg command line tool. The only translation unit that includes CLI11 (it costs
// several seconds of compile time per unit).
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <filesystem>
#include <iostream>
#include <set>

#include "commands.h"
#include "ssg/framework/error.h"
#include "ssg/framework/version.h"

namespace {

const std::set<std::string> kBuiltins = {"plugins", "validate", "run", "topics", "echo"};

std::filesystem::path ExeDir() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(".") : p.parent_path();
}

// Domain commands (ssg cs, ssg segment, ...) are separate executables ssg-<command>
// next to this one, git-style: the framework's tool stays free of grasping code, and
// each domain library brings its own command.
std::vector<std::string> DomainCommands() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(ExeDir(), ec)) {
    std::string name = e.path().filename().string();
    if (name.rfind("ssg-", 0) == 0 && access(e.path().c_str(), X_OK) == 0) out.push_back(name.substr(4));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && argv[1][0] != '-' && kBuiltins.count(argv[1]) == 0) {
    std::filesystem::path tool = ExeDir() / (std::string("ssg-") + argv[1]);
    if (access(tool.c_str(), X_OK) == 0) {
      execv(tool.c_str(), argv + 1);
      std::cerr << "ssg: cannot run " << tool << ": " << std::strerror(errno) << "\n";
      return 2;
    }
  }
  CLI::App app{"scoopgrasp: autonomous scoop grasping with the Soft ScoopGripper"};
  std::string domain_list;
  for (const auto& c : DomainCommands()) domain_list += " " + c;
  if (!domain_list.empty()) app.footer("Domain commands (ssg <command> --help):" + domain_list);
  app.set_version_flag("--version", SSG_VERSION_STRING);
  app.require_subcommand(1);

  bool json = false;
  auto* plugins = app.add_subcommand("plugins", "List every plugin found: id, kind, library, version");
  plugins->add_flag("--json", json, "JSON on stdout");
  std::string params_of;
  bool markdown = false;
  plugins->add_option("--params", params_of,
                      "list every parameter of this plugin: name, type, unit, default, range, "
                      "description");
  plugins->add_flag("--markdown", markdown, "with --params: the README table (Markdown)");

  std::string file;
  auto* validate = app.add_subcommand("validate", "Check a deployment file before anything starts");
  validate->add_option("file", file, "deployment YAML file")->required();
  validate->add_flag("--json", json, "JSON list of problems on stdout");

  std::string process, host;
  int domain = -1;
  auto* run = app.add_subcommand("run", "Run a deployment: every process, one process, or one host's");
  run->add_option("file", file, "deployment YAML file")->required();
  auto* proc_opt = run->add_option("--process", process, "run only this process, here, unsupervised");
  run->add_option("--host", host, "run the processes of this host (one command per machine)")
      ->excludes(proc_opt);
  run->add_option("--domain", domain, "override the file's DDS domain id")->check(CLI::Range(0, 230));

  ssg::cli::BusOptions bus;
  double duration_s = 1.0;
  auto add_bus = [&](CLI::App* cmd) {
    cmd->add_option("--domain", bus.domain, "DDS domain id")->check(CLI::Range(0, 230));
    cmd->add_option("--interface", bus.interfaces, "network interfaces to use (default: lo)");
    cmd->add_option("--peer", bus.peers, "unicast discovery peers");
  };
  auto* topics = app.add_subcommand("topics", "What is on the bus: topic, type, writers, readers, rate");
  add_bus(topics);
  topics->add_option("--duration", duration_s, "seconds to listen")->check(CLI::Range(0.1, 600.0));
  topics->add_flag("--json", json, "JSON on stdout");

  std::string topic;
  int count = 0;
  double timeout_s = 0;
  bool full = false;
  auto* echo = app.add_subcommand("echo", "Print the samples of a topic as JSON lines");
  echo->add_option("topic", topic, "topic name")->required();
  add_bus(echo);
  echo->add_option("-n,--count", count, "stop after this many samples (0 = run until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  echo->add_option("--timeout", timeout_s, "give up after this many seconds (0 = never)")
      ->check(CLI::NonNegativeNumber);
  echo->add_flag("--full", full, "print large arrays (point clouds) in full");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*plugins && !params_of.empty()) return ssg::cli::PluginParams(params_of, json, markdown);
    if (*plugins && markdown) {
      std::cerr << "ssg plugins: --markdown needs --params ID\n";
      return 2;
    }
    if (*plugins) return ssg::cli::Plugins(json);
    if (*validate) return ssg::cli::Validate(file, json);
    if (*run) return ssg::cli::Run(file, process, host, domain);
    if (*topics) return ssg::cli::Topics(bus, duration_s, json);
    if (*echo) return ssg::cli::Echo(bus, topic, count, timeout_s, full);
  } catch (const ssg::Error& e) {
    std::cerr << "ssg: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ssg: unexpected error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
