// Placeholder: filled by the CI-gate work (issue 5).
#pragma once
