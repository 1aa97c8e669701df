"""The instructor's tooling for the Rotations in 3D exercises.

:mod:`autograder.checks` is the contract every graded test cell uses;
:mod:`autograder.tasks` holds the checks of each assignment and
:mod:`autograder.diagnose` names the mistakes in wrong answers.
"""
