#!/usr/bin/env bash
# One man page of build/man, as help2man made it: it exists, man -l and groff render it with
# not one warning, its title names the program, section and the project's version, NAME names
# the program, and it has SYNOPSIS, DESCRIPTION and every section and text asked for.
#
#   man_page_test.sh PAGE NAME SECTION VERSION [section=TITLE | text=TEXT]...
#
# section=TITLE: a section of that title; text=TEXT: TEXT shown where the page is read.
set -u
page=$1 name=$2 section=$3 version=$4
shift 4
failed=0
fail() { printf 'man_page_test: %s: %s\n' "$page" "$*" >&2; failed=1; }

[ -s "$page" ] || { fail "missing or empty"; exit 1; }

# Every warning groff has (-ww), as man -l and as groff itself: a page that renders with any is
# a page some man reader garbles.
warnings=$(MANWIDTH=80 man --warnings=w -E UTF-8 -l "$page" 2>&1 >/dev/null)
[ $? -eq 0 ] || fail "man -l failed"
[ -z "$warnings" ] || fail "man -l warns: $warnings"
warnings=$(groff -man -Tutf8 -ww -z "$page" 2>&1)
[ $? -eq 0 ] || fail "groff failed"
[ -z "$warnings" ] || fail "groff warns: $warnings"

upper=${name^^}
th=$(grep -m1 '^\.TH ' "$page")
case "$th" in
    ".TH $upper \"$section\" "*) ;;
    *) fail "title is '$th', expected .TH $upper \"$section\"" ;;
esac
case "$th" in
    *"\"$name $version"*) ;;
    *) fail "title '$th' names no '$name $version'" ;;
esac

# NAME's line is "name \- description" (what whatis and apropos read).
name_line=$(sed -n '/^\.SH NAME$/{n;p;q}' "$page")
case "$name_line" in
    "$name \\- "?*) ;;
    *) fail "NAME line is '$name_line', expected '$name \\- …'" ;;
esac

# What a reader sees, wide enough that no line of it is broken.
rendered=$(MANWIDTH=200 man -E UTF-8 -l "$page" 2>/dev/null)

has_section() { grep -qx "\\.SH \"\\?$1\"\\?" "$page"; }
for s in SYNOPSIS DESCRIPTION; do
    has_section "$s" || fail "no $s section"
done
for want in "$@"; do
    case "$want" in
        section=*) has_section "${want#section=}" || fail "no ${want#section=} section" ;;
        text=*) grep -qF -- "${want#text=}" <<<"$rendered" || fail "shows no '${want#text=}'" ;;
        *) fail "bad argument '$want'" ;;
    esac
done

# The rendered NAME shows the program's name and a description.
grep -q "^ *$name - ." <<<"$rendered" || fail "the NAME shown does not read '$name - …'"
exit $failed
