# Round-trip time per command against the simulator on a real pty, parser throughput, IK.
jig_bench(bench_arm SOURCES bench_arm.cpp LIBS jig::arm Threads::Threads)
