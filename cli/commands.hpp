#pragma once

/// @file
/// One function per subcommand, each defined in its own `cli/<name>_command.cpp`. Each adds its
/// subcommand, options and callback to the application; main() only dispatches.

namespace CLI {
class App;
}

namespace pccbf::cli {


}  // namespace pccbf::cli
