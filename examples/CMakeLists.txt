# Examples are added by their issues.
