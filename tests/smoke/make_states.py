"""CTest fixture: build the smoke states the other smoke tests share (base, bed, NV
flow at 10, 19 and 24 degrees in mode particles; bed and 24 degree flow in mode mesh)."""
import smokelib

smokelib.make("flow", extra=["THETAS=10 19 24"])
smokelib.make("flow", mode="mesh", extra=["THETAS=24"])
