#!/usr/bin/env bash
# Fetch the pinned LAMMPS source tarball from Debian's source package.
#
# usage: fetch-lammps-source.sh DESTDIR
#
# The machine's apt configuration is left as it was: a private source list,
# list directory and cache are passed to apt-get with -o options. The mirror is
# the one this machine already uses for Debian (first URI of its configured
# Debian source); no host name is written anywhere.  The .dsc of this source
# package is missing on some mirrors, so apt-get may exit non-zero after it
# fetched the tarball: the caller verifies the tarball's sha256, not apt's exit.
set -euo pipefail

dest=${1:?usage: fetch-lammps-source.sh DESTDIR}
suite=${LAMMPS_DEBIAN_SUITE:-trixie}
version=${LAMMPS_DEBIAN_VERSION:-20250204+dfsg.1-2}

mirror=""
for f in /etc/apt/sources.list.d/*.sources; do
  [ -f "$f" ] || continue
  # deb822 stanza: take the URI of the stanza that serves a Debian suite
  mirror=$(awk '/^URIs:/{u=$2} /^Suites:/{ if ($0 ~ /(bookworm|trixie|stable|testing|sid)( |$)/ && u !~ /security/) {print u; exit} }' "$f")
  [ -n "$mirror" ] && break
done
if [ -z "$mirror" ] && [ -f /etc/apt/sources.list ]; then
  mirror=$(awk '$1=="deb" && $0 !~ /security/ {for(i=2;i<=NF;i++) if ($i ~ /^(https?|file):/) {print $i; exit}}' /etc/apt/sources.list)
fi
if [ -z "$mirror" ]; then
  echo "fetch-lammps-source: no Debian source found in /etc/apt; download" \
       "lammps_20250204+dfsg.1.orig.tar.xz yourself and pass it with -DLAMMPS_PINNED_TARBALL=PATH" >&2
  exit 1
fi

if ! command -v apt-get >/dev/null; then
  echo "fetch-lammps-source: apt-get not found; pass the tarball with -DLAMMPS_PINNED_TARBALL=PATH" >&2
  exit 1
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/lists/partial" "$work/cache/archives/partial" "$work/parts" "$dest"
keyring=/usr/share/keyrings/debian-archive-keyring.gpg
echo "deb-src [signed-by=$keyring] $mirror $suite main" > "$work/sources.list"
opts=(-o "Dir::Etc::SourceList=$work/sources.list" -o "Dir::Etc::SourceParts=$work/parts"
      -o "Dir::State::Lists=$work/lists" -o "Dir::Cache=$work/cache" -q)
apt-get "${opts[@]}" update
cd "$dest"
apt-get "${opts[@]}" source --download-only "lammps=$version" || \
  echo "fetch-lammps-source: apt-get source exited non-zero (a missing .dsc is expected); checking the tarball" >&2
ls -l "$dest"
