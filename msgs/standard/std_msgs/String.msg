# A string (e.g. YAML text).
string data
