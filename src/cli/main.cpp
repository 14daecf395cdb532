// telegrasp — dexterous teleoperation of robot hands (the command line; docs/ and `telegrasp --help`).
#include "commands.hpp"

int main(int argc, char** argv) { return telegrasp::cli::run_cli(argc, argv); }
