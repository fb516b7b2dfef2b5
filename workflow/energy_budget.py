#!/usr/bin/env python3
"""Energy budget of a flow or vibrate stage (workflow/vibrochute/energy.py):

    energy_budget.py DIR [--from T0] [--tolerance 0.002] [--check]
"""
import sys

from vibrochute.energy import main

if __name__ == "__main__":
    sys.exit(main())
