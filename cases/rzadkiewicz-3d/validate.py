#!/usr/bin/python3
"""Rzadkiewicz et al. (1997) sand slide in 3D: the measures of ../rzadkiewicz-2d/validate.py
(peak slide velocity, free surface at 0.4 s and 0.8 s over the flume's width, volumes), with
the 2D case's last profiles in the plot (the 2D-3D difference of the paper's Sec. 3.1).

    validate.py RES_DIR OUT_JSON
"""
import importlib.util
import os

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("rzadkiewicz_2d", os.path.join(HERE, "..", "rzadkiewicz-2d", "validate.py"))
module = importlib.util.module_from_spec(spec)
spec.loader.exec_module(module)

if __name__ == "__main__":
    module.main(dimension=3)
