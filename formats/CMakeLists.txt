# formats: see DESIGN.md
