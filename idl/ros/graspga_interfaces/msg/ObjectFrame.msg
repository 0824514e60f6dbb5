# The frame and length unit of the object's points; both come back in the result.
# Empty: "object".
string frame_id
# "m" or "mm"; empty: "m".
string unit
