# The chapters, in reading order.
format: jb-book
root: book/index
options:
  numbered: true
chapters:
  - file: book/01_introduction
  - file: book/02_problem
  - file: book/03_formulas
  - file: book/04_coiling_in
  - file: book/05_collision
  - file: book/06_min_pitch
  - file: book/07_limit_cycle
  - file: book/08_u_turn
  - file: book/09_head_speed
  - file: book/10_classroom
    sections:
      - file: book/10_lesson_1
      - file: book/10_lesson_2
      - file: book/10_handout
  - file: book/11_sensitivity
  - file: book/12_own_solver
  - file: book/13_writing_up
  - file: book/14_paper
