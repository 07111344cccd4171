# src/version/git_describe.cmake on trees made here (cmake -DGIT=... -DSCRIPT=... -DWORK=...
# -P this): no git, a tag, a dirty tree, a later commit, a tarball unpacked inside some other
# repository; and the source it writes rewritten only when its text changes, which is what keeps
# a build without a new commit from relinking every executable.
cmake_minimum_required(VERSION 3.25)

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/tree)
set(out ${WORK}/git_describe.cpp)

function(describe_into tree)
    execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${tree} -DOUTPUT=${out} -DGIT=${GIT}
                            -P ${SCRIPT} RESULT_VARIABLE status)
    if(NOT status EQUAL 0)
        message(FATAL_ERROR "git_describe.cmake failed on ${tree}: ${status}")
    endif()
endfunction()

# expect_describe(<legend> <regex>): the describe in the written source matches ^<regex>$ (is
# empty for an empty <regex>).
function(expect_describe legend regex)
    file(READ ${out} text)
    if(NOT text MATCHES "git_describe\\[\\] = \"([^\"]*)\";")
        message(SEND_ERROR "${legend}: no definition in\n${text}")
        return()
    endif()
    set(got "${CMAKE_MATCH_1}")
    if((regex STREQUAL "" AND got STREQUAL "")
       OR (NOT regex STREQUAL "" AND got MATCHES "^${regex}$"))
        message(STATUS "${legend}: '${got}'")
    else()
        message(SEND_ERROR "${legend}: describe '${got}', expected '${regex}'")
    endif()
endfunction()

function(git)
    execute_process(COMMAND ${GIT} -C ${WORK}/tree -c user.name=wake -c user.email=wake@localhost
                            -c commit.gpgsign=false -c tag.gpgsign=false ${ARGN}
                    RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE error)
    if(NOT status EQUAL 0)
        message(FATAL_ERROR "git ${ARGN}: ${error}")
    endif()
endfunction()

file(WRITE ${WORK}/tree/a.txt "one\n")
describe_into(${WORK}/tree)
expect_describe("no git checkout" "")

git(init -q)
git(add a.txt)
git(commit -q -m one)
git(tag v9.8.7)
describe_into(${WORK}/tree)
expect_describe("at a tag" "v9\\.8\\.7")

# Once more with nothing changed: the file keeps its time. A second's sleep first, so a rewrite
# would show in whole seconds on any filesystem.
file(TIMESTAMP ${out} before "%s")
execute_process(COMMAND ${CMAKE_COMMAND} -E sleep 1.1)
describe_into(${WORK}/tree)
file(TIMESTAMP ${out} after "%s")
if(NOT before STREQUAL after)
    message(SEND_ERROR "unchanged describe: the source was rewritten (${before} -> ${after})")
endif()

file(WRITE ${WORK}/tree/a.txt "two\n")
describe_into(${WORK}/tree)
expect_describe("a tracked file edited" "v9\\.8\\.7-dirty")
file(TIMESTAMP ${out} dirty "%s")
if(dirty STREQUAL after)
    message(SEND_ERROR "changed describe: the source kept its time")
endif()

git(commit -q -a -m two)
describe_into(${WORK}/tree)
expect_describe("a commit after the tag" "v9\\.8\\.7-1-g[0-9a-f]+")

# A tarball unpacked into a directory of some other repository: its own version alone, not the
# enclosing repository's describe.
file(MAKE_DIRECTORY ${WORK}/tree/wake-0.1.0/src)
describe_into(${WORK}/tree/wake-0.1.0)
expect_describe("a tree inside another repository" "")
