#!/usr/bin/env python3
"""Run one LIGGGHTS stage of a vibrochute case (workflow/vibrochute/stage.py):

    stage.py STAGE --dir DIR [--upstream DIR] [--scene NAME] [--accuracy NAME] [--var NAME=VALUE ...]
"""
import sys

from vibrochute.stage import main

if __name__ == "__main__":
    sys.exit(main())
