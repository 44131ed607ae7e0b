# cli: see DESIGN.md
