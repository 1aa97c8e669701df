"""nbgrader's configuration for the course: run nbgrader from this folder.

The source notebooks live in ``exercises/<assignment>/<assignment>.ipynb``;
``nbgrader generate_assignment`` writes the student versions to ``release/``
(not committed).
"""

import os

c = get_config()  # noqa: F821  (provided by nbgrader when it loads this file)

c.CourseDirectory.root = os.path.dirname(os.path.abspath(__file__))
c.CourseDirectory.source_directory = "exercises"
# A test cell runs a student's function on a few dozen inputs: seconds, not minutes.
c.Execute.timeout = 60
c.Execute.interrupt_on_timeout = True
c.ClearSolutions.code_stub = {"python": "# YOUR CODE HERE\nraise NotImplementedError()"}
c.ClearSolutions.text_stub = "YOUR ANSWER HERE"
