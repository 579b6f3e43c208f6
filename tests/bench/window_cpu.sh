#!/bin/sh
# The window's CPU use under Xvfb (issue 29), as a user's window runs (no script): the demo dragon with its
# clip playing, then paused with nothing moving (the timeline's Pause clicked with xdotool, where a first,
# scripted run found it). The process's utime+stime (/proc/PID/stat) is read 6 s after the window opened and
# 5 s later. Prints the CPU cores used over those 5 s.
# Usage: tests/bench/window_cpu.sh [build/app/tangible] [character.glb]   (needs xvfb-run, xdotool)
set -eu
exe=$(realpath "${1:-build/app/tangible}")
file=$(realpath "${2:-$(dirname "$0")/../../assets/dragon.glb}")
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export XDG_CONFIG_HOME="$dir/config" XDG_DATA_HOME="$dir/data"
# Where the timeline's Pause button is.
printf 'timeout 60\nwait 5\nhover timeline/Pause\nprobe %s/where.json\n' "$dir" > "$dir/where.txt"
xvfb-run -a -s '-screen 0 1400x900x24' "$exe" "$file" --script "$dir/where.txt" > "$dir/where.log" 2>&1
pause=$(python3 -c "import json,sys; w=json.load(open(sys.argv[1]))['widgets']['timeline/Pause']; print(int(w['x']+w['w']/2), int(w['y']+w['h']/2))" "$dir/where.json")
cat > "$dir/run.sh" <<RUN
#!/bin/sh
cpu() { awk '{print \$14 + \$15}' /proc/\$1/stat; }
"$exe" "$file" > "$dir/run.log" 2>&1 &
pid=\$!
sleep 6
a=\$(cpu \$pid); sleep 5; b=\$(cpu \$pid)
xdotool mousemove $pause click 1
sleep 1
xdotool mousemove 900 150
sleep 2
c=\$(cpu \$pid); sleep 5; d=\$(cpu \$pid)
kill \$pid
echo "\$a \$b \$c \$d"
RUN
chmod +x "$dir/run.sh"
ticks=$(xvfb-run -a -s '-screen 0 1400x900x24' "$dir/run.sh")
hz=$(getconf CLK_TCK)
echo "$(basename "$file"), load $(cut -d' ' -f1-3 /proc/loadavg):"
echo "$ticks $hz" | awk '{printf "  clip playing: %.3f cores over 5 s\n  paused, nothing moving: %.3f cores over 5 s\n", ($2-$1)/$5/5, ($4-$3)/$5/5}'
