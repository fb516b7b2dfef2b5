# Debian packages: checked on every call (fast), installed only when missing.
.PHONY: deps
deps:
	@workflow/install-deps.sh
