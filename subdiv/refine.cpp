// placeholder: refinement lands in refine.cpp
