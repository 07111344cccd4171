# Installing and packaging (label `install`): the build tree installed into a temporary prefix
# and run from there, and the Debian package made and checked. Each installs the whole tree, so
# they run one at a time, after everything is built.
add_test(NAME Install.IntoATemporaryPrefixAndRunFromThere
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
add_test(NAME Install.DebianPackageContentsAndLintian
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(Install.IntoATemporaryPrefixAndRunFromThere
                     Install.DebianPackageContentsAndLintian
                     PROPERTIES LABELS install RUN_SERIAL TRUE TIMEOUT 600)
