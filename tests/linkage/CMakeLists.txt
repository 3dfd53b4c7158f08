# Installs the build tree into a temporary prefix and builds an outside consumer against
# it twice: through find_package(doline CONFIG) and through pkg-config.
add_test(NAME linkage_install_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer
          ${CMAKE_CURRENT_BINARY_DIR}/work ${CMAKE_C_COMPILER})
set_tests_properties(linkage_install_consumer PROPERTIES LABELS verify TIMEOUT 300
  PASS_REGULAR_EXPRESSION "linkage: cmake ok.*linkage: pkg-config ok")
