#!/usr/bin/env bash
# Installs scoopgrasp into a temporary prefix, builds the example plugin out of tree
# against it with find_package(ssg) + ssg_add_plugin, and runs a deployment in which
# the installed ssg loads it from SSG_PLUGIN_PATH next to an installed plugin.
set -euo pipefail
build_dir=$1
src_dir=$2
domain=$(( 1 + $$ % 200 ))
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
gen=()
command -v ninja > /dev/null && gen=(-G Ninja)
cmake -S "$src_dir/tests/sdk/example_plugin" -B "$work/build" "${gen[@]}" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" > "$work/build.log" || { cat "$work/build.log"; exit 1; }

plugin_dir="$work/build/lib/ssg/plugins"
test -f "$plugin_dir/libssg_plugin_lab_counter.so" || { echo "plugin not built in $plugin_dir"; ls -R "$work/build"; exit 1; }

list=$(SSG_PLUGIN_PATH="$plugin_dir" "$work/prefix/bin/ssg" plugins --json)
echo "$list" | grep -q '"id": "lab.util.counter"' || { echo "lab.util.counter not listed:"; echo "$list"; exit 1; }
echo "$list" | grep -q '"id": "ssg.util.sequence_source"' || { echo "installed plugins not found:"; echo "$list"; exit 1; }

cat > "$work/lab.yaml" <<YAML
processes:
  - name: lab
    components:
      - name: source
        plugin: ssg.util.sequence_source
        parameters: {count: 0, rate_hz: 200, wait_for_readers: 1}
      - name: counter
        plugin: lab.util.counter
        parameters: {report_period_s: 0.2, stop_after: 40}
        remap: {in: out}
YAML
out=$(SSG_PLUGIN_PATH="$plugin_dir" timeout -s KILL 60 "$work/prefix/bin/ssg" run "$work/lab.yaml" --domain "$domain" 2>&1)
echo "$out"
echo "$out" | grep -q "requests shutdown (exit code 0): counted enough" || { echo "FAIL: the out-of-tree plugin did not run"; exit 1; }
echo "sdk_test: out-of-tree plugin built against the installed SDK and loaded: OK"
