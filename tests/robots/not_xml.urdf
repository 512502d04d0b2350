this is not XML: a robot file went wrong
