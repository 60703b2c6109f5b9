# Guest step (busybox sh, run by the kernel-in-the-loop /init): the footfollow program itself with
# motor.transport = "can" on vcan0, driving ff_kernel_fake_drives (two CiA 402 drives on their own
# raw socket) at the constant bring-up speed. Camera and light are the simulated world seen from a
# fixed pose (the base is a real CAN bus, so it does not move the world). Passes when footfollow
# exits 0, the drives fake's checks pass (non-zero target = the commanded speed, actual velocity
# reached it, target 0 and disabled after the shutdown) and the CSV's tick rows show the measured
# speed, and the supervisor never saw the link lost. Prints FF-FIGURE lines. See
# docs/kernel-tests.md.
# Timing margins: the guest is one emulated CPU that the loaded host deschedules for tens to
# hundreds of ms at a time, which stops the whole VM. The robot's 50 Hz tick with its 5 ms
# tolerance and 300 ms link/frame timeouts would then stop the run for reasons of the host, so the
# loop runs at 10 Hz with 90 ms tolerance and 1 s timeouts, and the light sensor (a normal-priority
# thread that the real-time threads starve on one CPU) is not required; the supervisor's own
# timing is tested on the host (tests/platform). The CAN path (NMT, SDO, enable, RPDO/SYNC/TPDO, quick stop,
# NMT pre-operational at close) is the robot's.
set -u
v_mps=0.2
if_name=${FF_TEST_VCAN:-vcan0}
cfg=/tmp/ff-can.toml
csv=/tmp/ff-can.csv
ready=/tmp/ff-drives.ready
uptime_ms() { awk '{printf "%d", $1 * 1000}' /proc/uptime; }

cat > "$cfg" <<EOF
[camera]
backend = "sim"
fps = 10.0
[motor]
transport = "can"
[can]
interface = "$if_name"
heartbeat_timeout_ms = 1000
[light]
backend = "sim"
[supervisor]
light_required = false
tick_tolerance_us = 90000
status_timeout_ms = 1000
frame_timeout_ms = 1000
[rt]
required = false
cpu = -1
tick_hz = 10.0
[log]
csv_path = "$csv"
[sim]
step = "constant"
constant_v_mps = $v_mps
geometry_block_px = 2
EOF

rm -f "$ready" "$csv"
ff_kernel_fake_drives --interface "$if_name" --seconds 120 --expect-v-mps "$v_mps" --ready "$ready" &
fake_pid=$!
i=0; while [ ! -e "$ready" ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i+1)); done
[ -e "$ready" ] || { echo "FAIL can-program: the drives fake did not start"; kill -TERM $fake_pid; wait $fake_pid; exit 1; }

t0_ms=$(uptime_ms)
footfollow --config "$cfg" --duration 3 > /tmp/ff-program.out 2>&1
ff_rc=$?
t1_ms=$(uptime_ms)
sed 's/^/footfollow| /' /tmp/ff-program.out
kill -TERM $fake_pid
wait $fake_pid
fake_rc=$?

rc=0
[ $ff_rc -eq 0 ] || { echo "FAIL can-program: footfollow exited $ff_rc"; rc=1; }
[ $fake_rc -eq 0 ] || { echo "FAIL can-program: the drives fake's checks failed (exit $fake_rc)"; rc=1; }
if [ -f "$csv" ]; then
  awk -F, 'NR > 1 && NF > 10 && $2 != "frame" {printf "csv| tick %s %s v_cmd=%s v_meas=%s late_ms=%.1f fault=%s\n", $3, $2, $7, $9, $4 / 1e6, $12}' "$csv"
  # One row per control tick (every kind but "frame"): the peak and last measured speed, ticks
  # within 5 % of the command, tick lateness, the first supervisor stop. A lost link fails.
  awk -F, -v want="$v_mps" -v wall_ms=$((t1_ms - t0_ms)) '
    NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    NF > 10 && $col["kind"] != "frame" {
      n++; v = $col["v_meas_mps"] + 0; last = v
      if (v > peak) peak = v
      if (v >= 0.95 * want && v <= 1.05 * want) { at++; if (first == "") first = $col["tick"] }
      if ($col["v_cmd_mps"] + 0 != 0) cmd++
      late = $col["late_ns"] / 1e6; if (late > late_max) late_max = late
      if (late > 20) late20++
      f = $col["fault"]
      if (f != "none" && f != "shutdown" && stop == "") stop = f " at tick " $col["tick"]
      if (f == "link_lost") lost++
    }
    END {
      printf "FF-FIGURE can-program footfollow over vcan: wall %d ms, %d tick rows (10 Hz), v_cmd != 0 in %d, v_meas_mps peak=%.4f last=%.4f, within 5%% of %.2f m/s in %d ticks (first at tick %s), tick late max %.1f ms (%d > 20 ms), supervisor stop: %s\n", wall_ms, n, cmd, peak, last, want, at, first == "" ? "-" : first, late_max, late20, stop == "" ? "none" : stop
      if (lost > 0) print "FAIL can-program: the supervisor saw the CAN link lost"
      exit (at > 0 && lost == 0 ? 0 : 1)
    }' "$csv" || { echo "FAIL can-program: $csv: no tick measured $v_mps m/s, or the link was lost"; rc=1; }
else
  echo "FAIL can-program: footfollow wrote no CSV log $csv"; rc=1
fi
[ $rc -eq 0 ] && echo "PASS can-program: footfollow drove the CiA 402 drives fake over $if_name"
exit $rc
