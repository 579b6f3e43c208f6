#!/usr/bin/env bash
# The Debian package on a system without the build (issue 30), by hand, as root: not a ctest (it needs real
# root for the overlay mounts). In a private mount namespace, a chroot whose /usr, /etc and /var are overlays
# of this machine's (writes go to a tmpfs; nothing of this machine changes) and which has no /work, no source
# or build tree: `dpkg -i` the package, run `tangible --headless` and `tangible info` on the installed dragon
# (and the window under xvfb-run when it is there), then `dpkg --purge` and check that no file of the package
# is left. The packages it depends on come from this machine, so this does not show that apt fetches them.
# Usage: sudo tests/build/deb_install_check.sh build/tangible_*.deb
set -euo pipefail
deb=$(realpath "$1")
[ "$(id -u)" -eq 0 ] || { echo "run as root (overlay mounts)"; exit 2; }
d=$(mktemp -d /tmp/tangible-deb-check.XXXXXX)
status=0
unshare -m --propagation private bash -s "$d" "$deb" <<'NS' || status=$?
set -euo pipefail
d=$1 deb=$2
mount -t tmpfs none "$d"
r=$d/root
mkdir -p "$r"
for dir in usr etc var; do
  mkdir -p "$d/up-$dir" "$d/wk-$dir" "$r/$dir"
  mount -t overlay overlay -o "lowerdir=/$dir,upperdir=$d/up-$dir,workdir=$d/wk-$dir,redirect_dir=on" "$r/$dir"
done
for l in bin lib lib64 sbin; do [ -L "/$l" ] && ln -s "usr/$l" "$r/$l"; done
mkdir -p "$r/dev" "$r/proc" "$r/sys" "$r/tmp" "$r/root" "$r/run"
mount --rbind /dev "$r/dev"
mount --rbind /proc "$r/proc"
mount --rbind /sys "$r/sys"
cp "$deb" "$r/tmp/tangible.deb"
cat > "$r/tmp/inside.sh" <<'IN'
set -euo pipefail
cd /tmp
echo "/work in the chroot: $([ -e /work ] && echo present || echo absent); tangible before: $(command -v tangible || echo none)"
dpkg -i /tmp/tangible.deb | grep -v '^Processing triggers'
env -u DISPLAY -u TANGIBLE_ASSETS tangible --headless --out /tmp/OUT 2> /tmp/headless.err > /tmp/headless.out
grep -q 'running the headless pipeline on /usr/share/tangible/dragon.glb' /tmp/headless.err
echo "headless: $(grep -o 'on /usr/share[^ ]*' /tmp/headless.err); outputs: $(ls /tmp/OUT | tr '\n' ' ')"
tangible info /usr/share/tangible/dragon.glb | grep -E '^ *joints'
if command -v xvfb-run > /dev/null; then
  xvfb-run -a tangible --screenshot /tmp/window.png > /tmp/window.log 2>&1
  echo "window under xvfb-run: $(stat -c %s /tmp/window.png) byte screenshot"
fi
dpkg -L tangible > /tmp/files
dpkg --purge tangible | grep -v '^Processing triggers'
left=0
while read -r f; do if [ -f "$f" ]; then echo "left behind: $f"; left=1; fi; done < /tmp/files
[ ! -e /usr/share/tangible ] || { echo "left behind: /usr/share/tangible"; left=1; }
echo "after purge: $(command -v tangible || echo 'no tangible'); package files left: $left"
exit $left
IN
chroot "$r" /bin/bash /tmp/inside.sh
NS
rmdir "$d"
exit $status
