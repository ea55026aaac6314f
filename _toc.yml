# The chapters, in reading order.
format: jb-book
root: book/01_introduction
chapters:
  - file: book/02_problem
  - file: book/03_formulas
  - file: book/04_coiling_in
