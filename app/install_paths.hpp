// Where the CLI finds its data files: the study files and the plot scripts beside them (studies/*.toml,
// studies/*.py), in an installed tree or in the source tree the binary was built from.
#pragma once
#include <filesystem>
#include <string>

namespace magpile::app {

// <prefix>/share/magpile/studies when this binary runs from an installed tree (<prefix>/bin/magpile, found
// through /proc/self/exe), else the studies/ folder of the source tree it was built from.
std::filesystem::path studies_dir();

// A study named as the docs name it ("studies/X.toml" or "X.toml") that is not there from the working folder:
// the file X.toml of studies_dir() if it has one; any other name is returned as given.
std::string resolve_study_file(const std::string& file);

}  // namespace magpile::app
