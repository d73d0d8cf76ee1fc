# Placeholder until the master issue.
