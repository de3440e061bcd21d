#!/usr/bin/env bash
# Installs the Debian packages the test suite uses when they are missing: the stock Lua
# interpreters the compat corpus runs on, the headers the loadable modules link against,
# luarocks (the rockspec is tested) and SWI-Prolog (the benchmarks' baseline).
# Needs root (apt-get); without it, prints what is missing and exits non-zero.
set -euo pipefail
packages=(lua5.1 lua5.4 luajit liblua5.1-0-dev liblua5.4-dev libluajit-5.1-dev pkg-config luarocks swi-prolog-nox)
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
[ "${#missing[@]}" -eq 0 ] && exit 0
if [ "$(id -u)" -ne 0 ] || ! command -v apt-get >/dev/null 2>&1; then
  echo "install-deps: missing Debian packages: ${missing[*]} (run as root to install them)" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq "${missing[@]}" >/dev/null
