"""Published tables (paper Tables 3-8, NASA TN D-7856 Appendix C) as package data, and loaders."""
