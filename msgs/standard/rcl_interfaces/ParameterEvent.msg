# Parameters of one node that were added, changed or removed at `stamp`.
# Published on /parameter_events; `node` is the node's fully qualified name.

builtin_interfaces/Time stamp
string node

Parameter[] new_parameters
Parameter[] changed_parameters
Parameter[] deleted_parameters
