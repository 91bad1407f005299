#!/bin/sh
# Creates an empty source file for every target each named package's Cargo.toml names (the
# library, the binaries, and declared tests, benches and examples), so that the Dockerfile
# can build the dependencies from the manifests and Cargo.lock alone: that layer then stays
# cached until a manifest or the lock file changes. Cargo refuses a manifest whose declared
# targets have no source file, hence one stub per target.
#
#   cargo-stubs.sh DIR...   (each DIR holds a workspace member's Cargo.toml)
set -eu

for dir in "$@"; do
(cd "$dir"
awk '
function flush() {
    if (kind == "") return
    if (path == "") {
        if (kind == "lib") path = "src/lib.rs"
        else if (kind == "bin") path = (name == package) ? "src/main.rs" : "src/bin/" name ".rs"
        else if (kind == "bench") path = "benches/" name ".rs"
        else if (kind == "test") path = "tests/" name ".rs"
        else if (kind == "example") path = "examples/" name ".rs"
    }
    print kind, path
    kind = ""; name = ""; path = ""
}
function value(line) { sub(/^[^=]*= *"/, "", line); sub(/".*$/, "", line); return line }
/^\[/ { flush() }
/^\[package\]/ { in_package = 1; next }
/^\[/ { in_package = 0 }
/^\[lib\]/ { kind = "lib" }
/^\[\[(bin|bench|test|example)\]\]/ { kind = $0; gsub(/[\[\]]/, "", kind) }
in_package && /^name *=/ { package = value($0) }
kind != "" && /^name *=/ { name = value($0) }
kind != "" && /^path *=/ { path = value($0) }
END { flush(); print "lib", "src/lib.rs" }
' Cargo.toml | sort -u | while read -r kind path; do
    mkdir -p "$(dirname "$path")"
    if [ "$kind" = lib ]; then : >"$path"; else echo 'fn main() {}' >"$path"; fi
done)
done
