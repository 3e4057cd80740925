# trajex-gui — the Qt6 desktop application, the only target that links Qt.
# Filled by the desktop application work; Qt6 is already found by the top level.
