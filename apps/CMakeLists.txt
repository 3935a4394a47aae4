# Every executable of the product, one folder each (apps/<name>, the binary's name). They are the
# only targets that link CLI11; command-line pieces several apps share are in apps/common.
add_subdirectory(common)
add_subdirectory(gleanmer-vp)
add_subdirectory(gleanmer-ref)
add_subdirectory(gleanmer-scene)
add_subdirectory(gleanmer-power-table)
add_subdirectory(gleanmer-power-estimate)
