# A parameter value: `type` (values in rcl_interfaces/ParameterType: 0 not set,
# 1 bool, 2 integer, 3 double, 4 string, 5 byte array, 6 bool array,
# 7 integer array, 8 double array, 9 string array) says which field holds it.

uint8 type

bool bool_value
int64 integer_value
float64 double_value
string string_value

byte[] byte_array_value
bool[] bool_array_value
int64[] integer_array_value
float64[] double_array_value
string[] string_array_value
