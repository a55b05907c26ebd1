#pragma once
// A header outside the node folder, reached through dfg_add_node(... INCLUDES include).
namespace offset_math {
inline double apply(double value, double offset) { return value + offset; }
}  // namespace offset_math
