# The include rules and the library graph against docs/architecture.md, and the checker's own
# negative controls (a tree that breaks each rule must be refused).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME architecture.layers
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME architecture.checker_catches_broken_rules
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py --self-test)
set_tests_properties(architecture.layers architecture.checker_catches_broken_rules
                     PROPERTIES LABELS cpu)
