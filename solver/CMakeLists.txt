# solver: see DESIGN.md
