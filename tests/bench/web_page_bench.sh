#!/usr/bin/env bash
# The browser page's frame time beside wake-view's, in one run, taking turns: for each run and
# particle count, the page's benchmark (web/src/bench.js, ?bench=N, through web/bench/
# page_bench.mjs) on each Chromium backend and wake-bench-view's sprite pass under
# tests/render/xvfb.sh, the same particles, camera and 1280×720 target; the order flips every
# run so that drift on a shared machine falls on both. Prints each pair and its ratio.
#
#   tests/bench/web_page_bench.sh [--particles "54000 200000 1000000"] [--frames 9] [--runs 2]
#                                 [--backends "llvmpipe swiftshader"] [--view-env "VAR=VALUE …"]
#
# Backends (page_bench.mjs): llvmpipe (Chromium in a window on Xvfb, ANGLE on Mesa's GL: the
# rasterizer wake-view draws with), llvmpipe-egl (headless, ANGLE on Mesa's GLES), swiftshader
# (headless, ANGLE on SwiftShader). WAKE_BENCH_VIEW names wake-bench-view (default
# build/release/tests/bench/wake-bench-view), CHROMIUM the browser. --view-env sets variables
# for wake-bench-view alone, e.g. GLIBC_TUNABLES=glibc.malloc.mmap_threshold=16384 to have its
# allocator hand Mesa's per-draw memory back to the kernel on every free, as Chromium's does.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
particles="54000 200000 1000000"
frames=9
runs=2
backends="llvmpipe swiftshader"
view_env=""
while [ $# -gt 0 ]; do
    case $1 in
        --particles) particles=$2; shift 2 ;;
        --frames) frames=$2; shift 2 ;;
        --runs) runs=$2; shift 2 ;;
        --backends) backends=$2; shift 2 ;;
        --view-env) view_env=$2; shift 2 ;;
        *) echo "web_page_bench: unknown option $1" >&2; exit 2 ;;
    esac
done
view_bin=${WAKE_BENCH_VIEW:-$root/build/release/tests/bench/wake-bench-view}
fail() { echo "web_page_bench: $*" >&2; exit 1; }
[ -x "$view_bin" ] || fail "no $view_bin (cmake --build build/release --target wake-bench-view)"
[ -d "$root/web/node_modules/puppeteer-core" ] || fail "no web/node_modules (cd web && npm ci)"
[ -f "$root/web/dist/assets/viewer.js" ] || fail "no web/dist (cd web && node build.mjs)"
xvfb=$root/tests/render/xvfb.sh
work=$(mktemp -d "${TMPDIR:-/tmp}/wake-page-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT

# The page's median frame on backend $1 at $2 particles, into $ms and $renderer.
page() {
    local cmd=(node "$root/web/bench/page_bench.mjs" --backend "$1" --particles "$2" --frames "$frames")
    [ "$1" = llvmpipe ] && cmd=("$xvfb" "${cmd[@]}")
    "${cmd[@]}" >"$work/page" 2>"$work/page.err" || fail "page, $1, $2: $(tail -n 5 "$work/page.err")"
    ms=$(cut -f 2 "$work/page")
    renderer=$(cut -f 5 "$work/page")
}
# wake-view's median sprite frame at $1 particles, into $ms and $renderer.
view() {
    # shellcheck disable=SC2086 # one word per variable
    "$xvfb" env $view_env "$view_bin" --particles "$1" --frames "$frames" >"$work/view" 2>&1 ||
        fail "wake-bench-view $1: $(tail -n 5 "$work/view")"
    ms=$(awk -v n="$1" '$1 == n {print $2}' "$work/view")
    renderer=$(sed -n 's/^renderer: \(.*\), [0-9]*x[0-9]*, median.*/\1/p' "$work/view")
    [ -n "$ms" ] || fail "wake-bench-view $1 printed no figure: $(cat "$work/view")"
}

echo "chromium: $("${CHROMIUM:-/usr/bin/chromium}" --version 2>/dev/null)"
echo "cpus: $(nproc), load before: $(cut -d ' ' -f 1-3 /proc/loadavg)"
[ -z "$view_env" ] || echo "wake-bench-view with: $view_env"
: >"$work/results"
: >"$work/renderers"
for run in $(seq 1 "$runs"); do
    for n in $particles; do
        order="page view"
        [ $((run % 2)) -eq 0 ] && order="view page"
        page_ms=()
        for side in $order; do
            if [ "$side" = view ]; then
                view "$n"
                view_ms=$ms
                printf 'wake-view\t%s\n' "$renderer" >>"$work/renderers"
            else
                for b in $backends; do
                    page "$b" "$n"
                    page_ms+=("$ms")
                    printf '%s\t%s\n' "$b" "$renderer" >>"$work/renderers"
                done
            fi
        done
        i=0
        for b in $backends; do
            printf '%s\t%s\t%s\t%s\t%s\n' "$run" "$n" "$b" "${page_ms[$i]}" "$view_ms" >>"$work/results"
            i=$((i + 1))
        done
    done
done
echo "load after: $(cut -d ' ' -f 1-3 /proc/loadavg)"
sort -u "$work/renderers" | sed 's/\t/: /'
echo
# Each pair, then each count and backend's ratio over the runs (lowest to highest).
awk -F '\t' '
    BEGIN {
        printf "%4s %10s %13s %10s %14s %7s\n", "run", "particles", "page backend", "page ms",
            "wake-view ms", "ratio"
    }
    {
        r = $4 / $5
        printf "%4s %10s %13s %10.2f %14.2f %7.2f\n", $1, $2, $3, $4, $5, r
        k = $2 "\t" $3
        if (!(k in lo)) { keys[++m] = k; lo[k] = r; hi[k] = r }
        if (r < lo[k]) lo[k] = r
        if (r > hi[k]) hi[k] = r
    }
    END {
        printf "\n%10s %13s %12s\n", "particles", "page backend", "ratio"
        for (i = 1; i <= m; ++i) {
            split(keys[i], f, "\t")
            printf "%10s %13s %5.2f-%.2f\n", f[1], f[2], lo[keys[i]], hi[keys[i]]
        }
    }
' "$work/results"
