"""The instructor's tooling for the Rotations in 3D exercises.

:mod:`autograder.checks` is the contract every graded test cell uses;
:mod:`autograder.tasks` holds the checks of each assignment and
:mod:`autograder.diagnose` names the mistakes in wrong answers.

``python -m autograder`` (:mod:`autograder.__main__`) releases the
assignments and grades a class with nbgrader: :mod:`~autograder.batch`
(workers, records, ``grades.csv``), :mod:`~autograder.course` (nbgrader's
configuration), :mod:`~autograder.sanitize` (test cells restored),
:mod:`~autograder.execute` (sandboxed run, judged outside),
:mod:`~autograder.sandbox` and :mod:`~autograder.runner` (bubblewrap, and
the student's side of it), :mod:`~autograder.scan` (tricks flagged).
The instructor's guide is ``autograder/GUIDE.md``.
"""
