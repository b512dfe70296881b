# Navigator faults for the soak run (on top of config/navigator.yaml; evaluate --navigator-params respawns the
# navigator): one goal in ten aborted 2 s after it was accepted, the action server 5 s late, and a crash at
# 90 s of sim time (roslaunch restarts it; the restarted navigator does not crash again).
fault_abort_share: 0.1
fault_abort_after: 2.0
fault_start_delay: 5.0
fault_exit_after: 90.0
