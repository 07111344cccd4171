# Writes OUT, a C++ source defining wake::web::assets() with every file under DIST as bytes:
# cmake -DDIST=… -DOUT=… -P embed_assets.cmake. index.html is served as "/", the rest under
# their paths. Run by src/web/CMakeLists.txt whenever a file of web/dist changes.
file(GLOB_RECURSE files RELATIVE ${DIST} ${DIST}/*)
list(SORT files)
set(body "")
set(table "")
set(i 0)
foreach(f IN LISTS files)
    file(READ ${DIST}/${f} hex HEX)
    string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${hex}")
    string(LENGTH "${hex}" hex_len)
    math(EXPR size "${hex_len} / 2")
    if(f MATCHES "\\.html$")
        set(type "text/html; charset=utf-8")
    elseif(f MATCHES "\\.js$")
        set(type "text/javascript; charset=utf-8")
    elseif(f MATCHES "\\.css$")
        set(type "text/css; charset=utf-8")
    elseif(f MATCHES "\\.png$")
        set(type "image/png")
    elseif(f MATCHES "\\.svg$")
        set(type "image/svg+xml")
    else()
        set(type "application/octet-stream")
    endif()
    if(f STREQUAL "index.html")
        set(path "/")
    else()
        set(path "/${f}")
    endif()
    string(APPEND body "const char file${i}[] = {${bytes} 0};\n")
    string(APPEND table "    {\"${path}\", \"${type}\", {file${i}, ${size}}},\n")
    math(EXPR i "${i} + 1")
endforeach()
file(WRITE ${OUT}.tmp "// Generated from web/dist by src/web/embed_assets.cmake: do not edit.
#include \"web/assets.hpp\"

#include <array>

namespace wake::web {

namespace {

${body}
const std::array<Asset, ${i}> table = {{
${table}}};

}  // namespace

std::span<const Asset> assets() noexcept {
    return table;
}

}  // namespace wake::web
")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
