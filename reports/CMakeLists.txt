# Tables, plots and report assembly (later issues).
