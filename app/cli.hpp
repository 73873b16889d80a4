// Shared pieces of the froth command line: exit statuses, option parsing with clear errors.
#pragma once

#include <boost/program_options.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace froth::cli {

namespace po = boost::program_options;

// Exit statuses of every sub-command.
constexpr int kOk = 0;
constexpr int kInvalid = 1;   // the froth is not valid (validate), or a check failed
constexpr int kBadInput = 2;  // unusable input: a file, a flag, a value
constexpr int kResumable = 3; // a run interrupted or out of budget, with a checkpoint

// Parses args against opts (positional names in pos). Prints help and returns false on
// --help; throws InputError for unknown or malformed options.
bool parse(const std::vector<std::string>& args, const po::options_description& opts,
           const po::positional_options_description& pos, po::variables_map& vm,
           const std::string& usage);

// Throws InputError if path exists and force is false.
void refuse_overwrite(const std::string& path, bool force);

// Runs `froth ARGV...` (argv[0] is the sub-command) and returns its exit status; every error
// becomes a message on stderr (dispatch.cpp).
int dispatch(const std::vector<std::string>& argv);

// A script of froth's scripts folder: $FROTH_SCRIPTS/name, else the first scripts/name found
// going up from the program's folder (the source tree of a build); empty if none.
std::filesystem::path script_path(const std::string& name);

int cmd_generate(const std::vector<std::string>& args);
int cmd_validate(const std::vector<std::string>& args);
int cmd_export(const std::vector<std::string>& args);
int cmd_run(const std::vector<std::string>& args);
int cmd_ensemble(const std::vector<std::string>& args);
int cmd_analyze(const std::vector<std::string>& args);
int cmd_bench(const std::vector<std::string>& args);

}  // namespace froth::cli
