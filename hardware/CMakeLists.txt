# hardware: the link to a target (issue 5). protocol/ is the Qt-free, allocation-free library shared
# with the targets; target/ is a target's side of the conversation (Qt-free too); the host side
# (transports, connection state machine, recording) is this folder's own library.
add_subdirectory(protocol)
add_subdirectory(target)
include(host.cmake)
add_subdirectory(ident_plan)
