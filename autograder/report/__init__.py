"""Report: what the instructor and the students read.

:mod:`~autograder.report.gradesheet` writes ``grades.csv`` and the summary;
:mod:`~autograder.report.lms` the LMS's gradebook import files;
:mod:`~autograder.report.feedback` renders the feedback pages;
:mod:`~autograder.report.formgrade` gives formgrader's pages the same offline MathJax.
"""
