# vertiplan-cli: operations command line over the HTTP API. The commands are
# a library so tests drive them in-process.
add_library(vertiplan_cli_commands STATIC cli_commands.cc)
target_link_libraries(vertiplan_cli_commands
  PUBLIC vertiplan_client
  PRIVATE vertiplan_options vertiplan_api)
add_executable(vertiplan-cli vertiplan_cli.cc)
target_link_libraries(vertiplan-cli PRIVATE vertiplan_options
  vertiplan_cli_commands CLI11::CLI11)
