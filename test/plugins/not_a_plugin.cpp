// A shared library that is not a dfg plugin (exports no dfg_plugin_abi).
extern "C" __attribute__((visibility("default"))) int some_function() { return 42; }
