# preproc: see DESIGN.md
