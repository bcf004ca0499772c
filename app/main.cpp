// magpile: command-line entry point. Subcommands live in app/cmd_*.cpp.
// Exit codes: 0 success, 2 bad input (nothing written), 3 a run that failed.
#include <iostream>

#include "app/command.hpp"
#include "core/common_params.hpp"
#include "core/errors.hpp"
#include "core/provenance.hpp"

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

void print_json(const nlohmann::json& j) { std::cout << j.dump() << std::endl; }

}  // namespace magpile::app

namespace {
bool has_subcommand(CLI::App& root, const std::string& name) {
  for (const auto* sc : root.get_subcommands([](const CLI::App*) { return true; }))
    if (sc->get_name() == name) return true;
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace magpile;
  set_command_line(argc, argv);
  CLI::App root{"magpile: magnetic cohesion and the stability of granular slopes (DEM + continuum)"};
  root.require_subcommand(1);
  root.set_version_flag("--version", std::string("magpile ") + MAGPILE_VERSION);
  for (auto& c : app::command_registry()) c.setup(root);
  if (argc > 1 && argv[1][0] != '-' && !has_subcommand(root, argv[1])) {
    std::string names;
    for (const auto* sc : root.get_subcommands([](const CLI::App*) { return true; }))
      names += (names.empty() ? "" : ", ") + sc->get_name();
    std::cerr << "magpile: error: unknown subcommand '" << argv[1] << "'; valid: " << names << "\n";
    return kExitInputError;
  }
  try {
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
  } catch (const std::exception& e) {
    std::cerr << "magpile: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
