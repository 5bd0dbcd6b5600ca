# Examples built with the project (the out-of-tree plugin templates in
# templates/ are built by the SDK test instead, against an installed ipem).
add_subdirectory(effectors)
