#!/usr/bin/env bash
# Fetch the SUNDIALS source tarball of Debian bookworm (the distribution's
# source package) into build/deps/src/, without touching the system's apt
# configuration: a private sources list, a private lists/ and cache dir.
#
# Usage: scripts/fetch_sundials.sh [DEST_DIR]      (default: build/deps/src)
# Prints the path of the upstream tarball (sundials_*.orig.tar.gz) on stdout.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dest="${1:-$here/build/deps/src}"
mkdir -p "$dest"

existing=$(ls "$dest"/sundials_*.orig.tar.* 2>/dev/null | head -n1 || true)
if [[ -n "$existing" ]]; then
    echo "$existing"
    exit 0
fi

# The mirror the machine is configured with (deb822 or one-line format).
mirror=""
if [[ -f /etc/apt/sources.list.d/debian.sources ]]; then
    mirror=$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources)
fi
if [[ -z "$mirror" && -f /etc/apt/sources.list ]]; then
    mirror=$(awk '$1 == "deb" && $0 !~ /security/ {for (i = 2; i <= NF; i++) if ($i ~ /^(https?|ftp):/) {print $i; exit}}' /etc/apt/sources.list)
fi
mirror="${mirror:-http://deb.debian.org/debian}"

apt_dir="$here/build/deps/apt"
mkdir -p "$apt_dir/lists/partial" "$apt_dir/cache/archives/partial"
list="$apt_dir/sources.list"
echo "deb-src [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] $mirror bookworm main" > "$list"

apt_opts=(
    -o "Dir::Etc::SourceList=$list"
    -o "Dir::Etc::SourceParts=/dev/null"
    -o "Dir::State::Lists=$apt_dir/lists"
    -o "Dir::Cache=$apt_dir/cache"
    -o "APT::Sandbox::User=root"
)
apt-get "${apt_opts[@]}" -qq update >&2
( cd "$dest" && apt-get "${apt_opts[@]}" -qq source --download-only sundials >&2 )

tarball=$(ls "$dest"/sundials_*.orig.tar.* 2>/dev/null | head -n1 || true)
if [[ -z "$tarball" ]]; then
    echo "fetch_sundials: no sundials_*.orig.tar.* in $dest" >&2
    exit 1
fi
echo "$tarball"
