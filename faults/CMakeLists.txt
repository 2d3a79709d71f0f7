# faults: added by the work-cell and fault work (issue 4)
