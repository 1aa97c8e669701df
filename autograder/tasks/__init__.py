"""The checks of each assignment: ``autograder.tasks.<chapter>`` registers its tasks."""
