// magpile: command-line entry point. Subcommands live in app/cmd_*.cpp.
// Exit codes: 0 success, 2 bad input (nothing written), 3 a run that failed, 128 + N a run stopped
// by signal N (after writing its checkpoint).
#include <csignal>
#include <iostream>
#include <new>

#include "app/command.hpp"
#include "core/common_params.hpp"
#include "core/errors.hpp"
#include "core/provenance.hpp"
#include "core/simd.hpp"

namespace magpile::app {

std::vector<CommandInfo>& command_registry() {
  static std::vector<CommandInfo> r;
  return r;
}
RegisterCommand::RegisterCommand(std::string name, std::function<void(CLI::App&)> setup) {
  command_registry().push_back({std::move(name), std::move(setup)});
}

namespace {
std::vector<std::pair<int, std::function<void(ParamSchema&)>>>& schema_blocks() {
  static std::vector<std::pair<int, std::function<void(ParamSchema&)>>> b;
  return b;
}
const RegisterSchema core_block(0, declare_common_parameters);
}  // namespace

RegisterSchema::RegisterSchema(int order, std::function<void(ParamSchema&)> declare) {
  schema_blocks().emplace_back(order, std::move(declare));
}

const ParamSchema& full_schema() {
  static const ParamSchema schema = [] {
    auto blocks = schema_blocks();
    std::stable_sort(blocks.begin(), blocks.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    ParamSchema s;
    for (auto& [order, declare] : blocks) declare(s);
    return s;
  }();
  return schema;
}

void add_param_options(CLI::App* cmd, ParamOptions& opts) {
  cmd->add_option("--config,-c", opts.config, "TOML parameter file");
  cmd->add_option("--preset", opts.preset, "parameter preset (2d: thesis Table 2.1, 3d: Table 2.2)");
  cmd->add_option("--set", opts.sets, "override a parameter: --set key=value (repeatable)")->allow_extra_args(false);
}

Params resolve(const ParamOptions& opts) { return Params::resolve(full_schema(), opts.preset, opts.config, opts.sets); }

// Every command's --json says which SIMD target its kernels ran on (core/simd.hpp).
void print_json(const nlohmann::json& j) {
  if (j.is_object() && !j.contains("simd_target")) {
    nlohmann::json out = j;
    out["simd_target"] = simd::target();
    std::cout << out.dump() << std::endl;
    return;
  }
  std::cout << j.dump() << std::endl;
}

}  // namespace magpile::app

namespace {
std::vector<CLI::App*> subcommands_of(CLI::App* app) {
  return app->get_subcommands([](const CLI::App*) { return true; });
}

// The words naming (sub)commands at the front of argv must name real ones; CLI11 would report an
// unknown one as an unexpected argument without naming what it was looking for. Returns the message
// for the first word that names none, or "" if all do.
std::string unknown_subcommand(CLI::App& root, int argc, char** argv) {
  CLI::App* at = &root;
  std::string path = "magpile";
  for (int k = 1; k < argc; ++k) {
    const std::string word = argv[k];
    const auto subs = subcommands_of(at);
    if (word.empty() || word[0] == '-' || subs.empty()) return "";
    CLI::App* next = nullptr;
    std::string names;
    for (auto* sc : subs) {
      if (sc->get_name() == word) next = sc;
      names += (names.empty() ? "" : ", ") + sc->get_name();
    }
    if (!next) return "unknown subcommand '" + word + "'" + (at == &root ? "" : " of '" + path + "'") + "; valid: " + names;
    at = next;
    path += " " + word;
  }
  return "";
}
}  // namespace

int main(int argc, char** argv) {
  using namespace magpile;
  set_command_line(argc, argv);
  CLI::App root{"magpile: magnetic cohesion and the stability of granular slopes (DEM + continuum)"};
  root.require_subcommand(1);
  root.set_version_flag("--version", std::string("magpile ") + MAGPILE_VERSION);
  for (auto& c : app::command_registry()) c.setup(root);
  if (const std::string bad = unknown_subcommand(root, argc, argv); !bad.empty()) {
    std::cerr << "magpile: error: " << bad << "\n";
    return kExitInputError;
  }
  // Past a file-size limit (ulimit -f) a write fails with EFBIG, which the writer reports by name,
  // instead of the process being killed with no message.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    simd::apply_environment();  // MAGPILE_SIMD, checked before any work
    root.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    root.exit(e);  // prints the message and usage hint
    return kExitInputError;
  } catch (const ExitCode& e) {
    return e.code;
  } catch (const InputError& e) {
    std::cerr << "magpile: error: " << e.what() << "\n";
    return kExitInputError;
  } catch (const RunError& e) {
    std::cerr << "magpile: run failed: " << e.what() << "\n";
    return kExitRunError;
  } catch (const Interrupted& e) {
    std::cerr << "magpile: " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    std::cerr << "magpile: run failed: out of memory\n";
    return kExitRunError;
  } catch (const std::exception& e) {
    std::cerr << "magpile: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
