"""Simulator tests (closed loop, lidar, laps, worlds, rooms, plots)."""
