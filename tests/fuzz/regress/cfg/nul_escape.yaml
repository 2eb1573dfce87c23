name: "clo\0ud"
