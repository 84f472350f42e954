# A simulation participant's acknowledgement that it has processed everything up to `stamp`.
# The lock-step sim clock advances /clock only when every live participant has acknowledged the
# current time, so the clock never runs ahead of what the nodes can keep up with.
string node                  # resolved node name
time stamp                   # sim time fully processed
float64 period               # s until this node is next due (its timer period)
