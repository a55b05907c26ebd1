# The layer check (cmake/dfg_layers.cmake) stops a configuration that breaks a rule, with both
# targets named, and passes one that keeps them.
set(_project ${CMAKE_CURRENT_SOURCE_DIR}/project)
function(dfg_layers_case name expect)
  add_test(NAME layers_${name}
    COMMAND ${CMAKE_COMMAND} -S ${_project} -B ${CMAKE_CURRENT_BINARY_DIR}/${name}
            -DDFG_ROOT=${PROJECT_SOURCE_DIR} -DCASE=${name})
  set_tests_properties(layers_${name} PROPERTIES LABELS "unit;layers" PASS_REGULAR_EXPRESSION "${expect}")
endfunction()
dfg_layers_case(clean "layers: clean")
dfg_layers_case(node_links_node "node a \\(dfg_a_obj\\) links node target dfg_b_obj")
dfg_layers_case(node_includes_node "node a \\(dfg_a_obj\\) includes another node's folder")
dfg_layers_case(library_links_node "library dfg_shared links node target dfg_b_obj")
dfg_layers_case(library_includes_node "library dfg_shared includes node folder")
dfg_layers_case(framework_links_library "framework target dfg_framework links dfg_shared")

# What CMake cannot see: a source that includes another folder's file by a relative path.
add_test(NAME layers_sources COMMAND bash -c
  "cd ${PROJECT_SOURCE_DIR} && if git grep -nE '#include *\"(\\.\\./|nodes/)' -- framework libs nodes; then echo 'a source includes a file outside its folder by path: use the library target'; exit 1; else echo 'layers: sources clean'; fi")
set_tests_properties(layers_sources PROPERTIES LABELS "unit;layers" PASS_REGULAR_EXPRESSION "layers: sources clean")
