format: jb-book
root: intro
parts:
  - caption: The thesis, recomputed
    chapters:
      - file: exposure
      - file: ocp
      - file: milp
      - file: risk
      - file: probabilistic
      - file: graph
      - file: study
  - caption: Beyond the thesis
    chapters:
      - file: beyond
      - file: coop
      - file: autopilot
  - caption: Derivations and errata
    chapters:
      - file: derivations
      - file: errata
  - caption: Accounting
    chapters:
      - file: status
      - file: bibliography
