"""The LaTeX writeup: macros from one run's result files, and the PDF build."""
