// The remote mode of the commands: --server URL (repeatable, or CONNECT2D_SERVER=url,url),
// --server-timeout and --token (or CONNECT2D_TOKEN) make a connect2d::client::Client, and its
// failures become the command line's errors and exit statuses.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "args.hpp"
#include "connect2d/client/client.hpp"

namespace connect2d::cli {

// Adds --server, --server-timeout and --token; `server_help` says what --server does for the command.
void add_remote_options(ArgParser& parser, const std::string& server_help);

// The URLs of a comma-separated list (CONNECT2D_SERVER), blanks around them removed.
std::vector<std::string> server_list(const std::string& text);

// The client for --server (or CONNECT2D_SERVER); nullptr when neither is given, for the local mode.
// Throws UsageError for a bad URL or timeout, and for --server-timeout or --token without a server.
std::unique_ptr<client::Client> remote_client(const ParsedArgs& args);

// Rethrows a failed request as the command line's error: a refused option is a usage error (2); a
// refused input (400, 413, 415, 422) a bad input (3) whose message starts with `source`; anything
// else, an unreachable server included, an I/O error (4).
[[noreturn]] void rethrow_remote(const client::ClientError& error, const std::string& source);

}  // namespace connect2d::cli
