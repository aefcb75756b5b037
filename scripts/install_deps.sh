#!/usr/bin/env bash
# Install the Debian packages in scripts/deps.txt (and any extra list files given as
# arguments) that are missing. Idempotent: runs `apt-get update` only when something is missing.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
lists=("$here/deps.txt" "$@")
missing=()
for list in "${lists[@]}"; do
  while read -r pkg; do
    [[ -z "$pkg" || "$pkg" == \#* ]] && continue
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done < "$list"
done
if ((${#missing[@]})); then
  echo "install_deps: installing ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "install_deps: all packages present"
fi
