#!/usr/bin/env bash
# An installed copy (issue 30). `cmake --install BUILD --prefix P` into a scratch folder, then the prefix
# moved to P2 (so nothing can rely on the install path), then, by mode:
#   run       P2/bin/tangible --headless --out OUT and P2/bin/tangible info P2/share/tangible/dragon.glb, with
#             TANGIBLE_ASSETS unset, from a scratch folder, and the source and build trees hidden (an empty
#             tmpfs mounted over them in a private mount namespace, `unshare -rm`; where user namespaces are not
#             allowed the trees stay visible and the test says so): both succeed and the headless job says it
#             read P2/share/tangible/dragon.glb.
#   validate  desktop-file-validate on the desktop entry, appstreamcli validate --no-net on the metainfo,
#             update-mime-database on the MIME package, the man page lists every command (skipped visibly
#             when a tool is absent: build.sh installs them for the test command).
# Usage: installed_copy.sh run|validate SOURCE_DIR BUILD_DIR
set -euo pipefail
mode=$1 src=$(realpath "$2") build=$(realpath "$3")
skip() { echo "TANGIBLE-TEST-SKIPPED: $*"; exit 0; }
scratch=$(mktemp -d "${TMPDIR:-/tmp}/tangible-installed-$mode.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
if [ "$mode" = validate ]; then
  for tool in desktop-file-validate appstreamcli update-mime-database; do
    command -v "$tool" >/dev/null || skip "$tool is absent (Debian packages desktop-file-utils, appstream, shared-mime-info)"
  done
fi
cmake --install "$build" --prefix "$scratch/P" > "$scratch/install.log" 2>&1 || { cat "$scratch/install.log"; exit 1; }
mv "$scratch/P" "$scratch/P2"
P2=$scratch/P2
for f in bin/tangible share/tangible/dragon.glb share/tangible/kits/default.json \
         share/applications/org.tangible.Tangible.desktop share/icons/hicolor/scalable/apps/org.tangible.Tangible.svg \
         share/icons/hicolor/256x256/apps/org.tangible.Tangible.png share/mime/packages/org.tangible.Tangible.xml \
         share/metainfo/org.tangible.Tangible.metainfo.xml share/man/man1/tangible.1.gz; do
  [ -f "$P2/$f" ] || { echo "not installed: $f"; exit 1; }
done

if [ "$mode" = validate ]; then
  desktop-file-validate "$P2/share/applications/org.tangible.Tangible.desktop"
  appstreamcli validate --no-net "$P2/share/metainfo/org.tangible.Tangible.metainfo.xml"
  XDG_DATA_DIRS="$P2/share" update-mime-database "$P2/share/mime"  # (the variable: no note that P2 is not searched)
  for t in model/x-vrm application/x-tangible-project; do
    [ -f "$P2/share/mime/$t.xml" ] || { echo "update-mime-database did not register $t"; exit 1; }
  done
  man=$(gzip -dc "$P2/share/man/man1/tangible.1.gz" | sed 's/\\-/-/g')
  for cmd in $(env -u DISPLAY "$P2/bin/tangible" --help | sed -n '/^Subcommands:/,$p' | sed -n 's/^  \([a-z-]*\) .*/\1/p'); do
    grep -qx "\.SS $cmd" <<<"$man" || { echo "man page: no section for '$cmd'"; exit 1; }
  done
  grep -q -- '--headless' <<<"$man" || { echo "man page: no --headless"; exit 1; }
  echo "installed desktop files valid; man page lists every command"
  exit 0
fi

# run: the installed copy on its own, from a scratch folder, with the trees it came from out of reach.
cd "$scratch"
cat > "$scratch/job.sh" <<JOB
set -euo pipefail
hidden=no
if mount -t tmpfs none "$src" 2>/dev/null; then
  case "$build/" in "$src"/*) ;; *) mount -t tmpfs none "$build" ;; esac
  [ ! -e "$src/assets/dragon.glb" ] && [ ! -e "$build/app/tangible" ] && hidden=yes
fi
echo "source and build trees hidden: \$hidden"
env -u TANGIBLE_ASSETS -u DISPLAY "$P2/bin/tangible" --headless --out "$scratch/OUT" > "$scratch/headless.out" 2> "$scratch/headless.err"
env -u TANGIBLE_ASSETS "$P2/bin/tangible" info "$P2/share/tangible/dragon.glb" > "$scratch/info.out"
JOB
if unshare -rm true 2>/dev/null; then
  unshare -rm bash "$scratch/job.sh" > "$scratch/job.log" 2>&1 || { cat "$scratch/job.log" "$scratch"/headless.* 2>/dev/null; exit 1; }
else
  echo "unshare -rm is not allowed here: the source and build trees stay visible for the run"
  bash "$scratch/job.sh" > "$scratch/job.log" 2>&1 || { cat "$scratch/job.log" "$scratch"/headless.* 2>/dev/null; exit 1; }
fi
cat "$scratch/job.log"
grep -q "running the headless pipeline on $P2/share/tangible/dragon.glb" "$scratch/headless.err" ||
  { echo "the headless job did not read the installed dragon:"; cat "$scratch/headless.err"; exit 1; }
[ -n "$(ls -A "$scratch/OUT")" ] || { echo "the headless job wrote nothing to OUT"; exit 1; }
grep -qi "joint" "$scratch/info.out" || { echo "tangible info printed no joints:"; cat "$scratch/info.out"; exit 1; }
echo "installed copy at a moved prefix: headless job $(grep -o "on $P2[^ ]*" "$scratch/headless.err"), outputs: $(ls "$scratch/OUT" | tr '\n' ' ')"
