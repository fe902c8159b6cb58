#!/usr/bin/python3
"""Figures of one soak run (scripts/run_soak.sh writes the inputs into its output directory):

    /usr/bin/python3 scripts/soak_report.py OUT_DIR RATE_HZ NODE_ALIVE NODE_START_WALL_S

receives.csv (scripts/soak_recorder.py), heaptrack.txt and massif.out (heaptrack_print). Prints the
receives, the largest gap between receives in periods (after the first 10 s of sim time) and how many
gaps exceed 2 periods, the fewest messages in any window of 10 periods, the status counts, and the heap:
peak, leaked at exit, at sim minute 5 and at the end and the growth between them. Exit 0 when the node
was alive at the end and no gap exceeded 2 periods.
"""
import bisect
import csv
import re
import sys


def main():
    out, rate_hz, alive, node_start = sys.argv[1], float(sys.argv[2]), sys.argv[3] == "1", float(sys.argv[4])
    period = 1.0 / rate_hz
    rows = list(csv.DictReader(open(out + "/receives.csv")))
    # Messages the node publishes before the bag's first /clock carry sim time 0: not part of the run.
    before_clock = sum(1 for r in rows if float(r["receive_sim_s"]) == 0.0)
    rows = [r for r in rows if float(r["receive_sim_s"]) > 0.0]
    sim = [float(r["receive_sim_s"]) for r in rows]
    wall = [float(r["receive_wall_s"]) for r in rows]
    status = [int(r["status"]) for r in rows]
    t0 = sim[0]
    span = sim[-1] - t0
    print("receives: %d over %.0f s sim (%.3f per period; %d before the first clock message dropped); "
          "status OK/DEGRADED/FAILSAFE: %d/%d/%d" % (len(sim), span, len(sim) / (span / period), before_clock,
                                                     status.count(0), status.count(1), status.count(2)))
    steady = [(b - a, a - t0) for a, b in zip(sim, sim[1:]) if a - t0 >= 10.0]
    gap, at = max(steady)
    over = sorted((g for g in steady if g[0] > 2.0 * period + 1e-6), reverse=True)
    print("largest gap between receives: %.3f s = %.2f periods (at sim %.0f s); gaps over 2 periods: %d%s" % (
        gap, gap / period, at, len(over),
        " (" + ", ".join("%.2f at %.0f s" % (g / period, a) for g, a in over[:8]) + (", ..." if len(over) > 8 else "") + ")"
        if over else ""))
    # Fewest messages in any window of 10 periods (the timer catches up after a late callback).
    fewest, j = len(sim), 0
    for i in range(len(sim)):
        while sim[i] - sim[j] > 10.0 * period:
            j += 1
        if sim[i] - t0 >= 10.0 + 10.0 * period:
            fewest = min(fewest, i - j + 1)
    print("fewest messages in any 10-period window: %d" % fewest)
    text = open(out + "/heaptrack.txt").read()
    peak = re.search(r"peak heap memory consumption: (.*)", text)
    leaked = re.search(r"total memory leaked: (.*)", text)
    print("heaptrack: peak heap %s; leaked at exit %s" % (peak.group(1) if peak else "?", leaked.group(1) if leaked else "?"))
    # Heap over time from the massif export (time in s since the profiled process started), mapped to
    # sim time through the recorder's wall clock.
    massif = open(out + "/massif.out").read()
    snapshots = [(float(m.group(1)), int(m.group(2))) for m in re.finditer(r"time=([0-9.]+)\nmem_heap_B=(\d+)", massif)]
    if snapshots:
        times = [t for t, _ in snapshots]

        def heap_at_sim(target_s):
            i = min(bisect.bisect_left(sim, t0 + target_s), len(sim) - 1)
            j = max(bisect.bisect_right(times, wall[i] - node_start) - 1, 0)  # last snapshot at or before it
            return snapshots[j][1], sim[i] - t0

        h5, s5 = heap_at_sim(300.0 if span > 600.0 else 0.25 * span)
        hend, send = heap_at_sim(span)
        print("heap at sim %.0f s: %.3f MB; at sim %.0f s: %.3f MB; growth %.3f MB (%.1f %%); %d snapshots, max %.2f MB" % (
            s5, h5 / 1e6, send, hend / 1e6, (hend - h5) / 1e6, 100.0 * (hend - h5) / h5, len(snapshots),
            max(h for _, h in snapshots) / 1e6))
    ok = alive and not over
    print("soak: %s" % ("ok" if ok else "FAILED (%s)" % ("node not running at the end" if not alive else "gaps over 2 periods")))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
