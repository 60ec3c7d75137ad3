#!/usr/bin/env bash
# Plugin READMEs carry their parameter table between two markers:
#   <!-- BEGIN generated: ssg plugins --params PLUGIN_ID --markdown -->
#   ...
#   <!-- END generated -->
# This script regenerates those tables from the code (`update`, the default) or fails
# when one differs from the code, or when a plugin that declares parameters has no
# README table (`check`, run by ctest as PluginReadmeParams).
#   scripts/plugin-param-docs.sh [update|check] [BUILD_DIR]
set -euo pipefail
mode=${1:-update}
build=${2:-build}
root=$(cd "$(dirname "$0")/.." && pwd)
ssg="$build/bin/ssg"
case "$mode" in update|check) ;; *) echo "usage: $0 [update|check] [BUILD_DIR]" >&2; exit 2 ;; esac
[ -x "$ssg" ] || { echo "$0: no $ssg: build first" >&2; exit 2; }

begin_re='^<!-- BEGIN generated: ssg plugins --params ([a-z0-9_.]+) --markdown -->$'
failed=0
declare -A documented
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
while IFS= read -r readme; do
  grep -Eq "$begin_re" "$readme" || continue
  out="$tmp/readme"
  : > "$out"
  in_block=0
  while IFS= read -r line || [ -n "$line" ]; do
    if [[ $in_block == 0 && $line =~ $begin_re ]]; then
      id=${BASH_REMATCH[1]}
      documented[$id]=$readme
      printf '%s\n' "$line" >> "$out"
      if ! "$ssg" plugins --params "$id" --markdown >> "$out" 2> "$tmp/err"; then
        echo "$readme: ssg plugins --params $id failed: $(cat "$tmp/err")" >&2
        failed=1
      fi
      in_block=1
    elif [[ $in_block == 1 ]]; then
      if [[ $line == '<!-- END generated -->' ]]; then
        printf '%s\n' "$line" >> "$out"
        in_block=0
      fi
    else
      printf '%s\n' "$line" >> "$out"
    fi
  done < "$readme"
  if [[ $in_block == 1 ]]; then
    echo "$readme: a BEGIN generated marker without '<!-- END generated -->'" >&2
    failed=1
    continue
  fi
  if ! cmp -s "$out" "$readme"; then
    if [[ $mode == check ]]; then
      echo "$readme: its parameter table differs from the code (run scripts/plugin-param-docs.sh update):" >&2
      diff "$readme" "$out" >&2 || true
      failed=1
    else
      cp "$out" "$readme"
      echo "updated $readme"
    fi
  fi
done < <(find "$root/plugins" -name README.md | sort)

# Every in-tree plugin with parameters has its table somewhere.
while IFS= read -r id; do
  [[ -n ${documented[$id]:-} ]] && continue
  params=$("$ssg" plugins --params "$id" --json)
  if [[ $params == *'"name"'* ]]; then
    echo "plugin $id declares parameters but no plugins/**/README.md has its generated table" >&2
    failed=1
  fi
done < <("$ssg" plugins --json | sed -n 's/^ *"id": "\(ssg\.[^"]*\)",\?$/\1/p' | grep -v '^ssg\.test\.')

[[ $failed == 0 ]] && [[ $mode == check ]] && echo "plugin READMEs: every parameter table matches the code"
exit $failed
