# postproc: see DESIGN.md
